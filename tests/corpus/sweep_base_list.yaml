# expect: error base
{"name": "s", "kind": "sweep", "base": [1, 2], "vary": [{"path": "walkers.0.u0", "values": [5]}]}