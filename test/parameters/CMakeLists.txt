# tests of the parameters module
