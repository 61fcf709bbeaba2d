# expect: either analysis.end
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "analysis": {"end": 1e+308}}