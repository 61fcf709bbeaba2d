# expect: error duration
{"name": "t", "duration": true, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}}