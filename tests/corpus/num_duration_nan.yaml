# expect: error duration
{"name": "t", "duration": .nan, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}}