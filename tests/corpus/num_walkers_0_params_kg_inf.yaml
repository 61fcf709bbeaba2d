# expect: error walkers[0].params.kg
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"kg": .inf}}], "output": {"rerun": false, "figures": false}}