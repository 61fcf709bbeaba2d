# expect: error duration
{"name": "t", "duration": "5", "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}}