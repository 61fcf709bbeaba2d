# expect: error walkers[0].params.I1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"I1": -.inf}}], "output": {"rerun": false, "figures": false}}