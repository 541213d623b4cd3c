# board: eval
