name: ../../x
