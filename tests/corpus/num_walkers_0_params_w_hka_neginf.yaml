# expect: error walkers[0].params.w_hka
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"w_hka": -.inf}}], "output": {"rerun": false, "figures": false}}