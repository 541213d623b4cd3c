# tests of boards/eval
