,daruE:
