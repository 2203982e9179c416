# expect: expected a map
schema: 1
mechanism: four_bar
time: {end: 1, steps: 10}
