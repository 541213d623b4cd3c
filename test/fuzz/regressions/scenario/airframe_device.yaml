airframe: /dev/zero
