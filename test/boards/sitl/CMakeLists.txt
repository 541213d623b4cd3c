# tests of boards/sitl
