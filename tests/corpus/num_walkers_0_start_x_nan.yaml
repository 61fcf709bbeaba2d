# expect: error walkers[0].start.x
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "start": {"x": .nan}}], "output": {"rerun": false, "figures": false}}