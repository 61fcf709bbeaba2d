# expect: error walkers[0].params.bg
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"bg": -.inf}}], "output": {"rerun": false, "figures": false}}