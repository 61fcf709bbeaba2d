# expect: error walkers[0].start.spread
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "start": {"spread": -.inf}}], "output": {"rerun": false, "figures": false}}