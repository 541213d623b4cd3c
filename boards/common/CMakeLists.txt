# board: common
