# expect: error integration.fall_height
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "integration": {"fall_height": true}}