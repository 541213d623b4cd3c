name: a
duration_s: '5'
