# expect: error walkers[0].params.l1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"l1": -.inf}}], "output": {"rerun": false, "figures": false}}