airframe: /tmp
