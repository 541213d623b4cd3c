# sources of the parameters module
