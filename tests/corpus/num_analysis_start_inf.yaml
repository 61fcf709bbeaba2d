# expect: error analysis.start
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "analysis": {"start": .inf}}