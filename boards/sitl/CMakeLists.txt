# board: sitl
