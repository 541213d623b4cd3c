# tests of boards/common
