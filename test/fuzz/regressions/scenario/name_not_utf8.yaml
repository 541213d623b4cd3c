name: "bad ÿ name"
