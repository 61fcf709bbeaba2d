# expect: either analysis.start
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "analysis": {"start": 5e-324}}