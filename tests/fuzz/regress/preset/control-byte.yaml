model: x
