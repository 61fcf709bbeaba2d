# expect: error vary
{"name": "s", "kind": "sweep", "base": {"name": "b", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}}, "vary": []}