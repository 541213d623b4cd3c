# tests of the lateral_limit module
