# expect: error base
{"name": "s", "kind": "sweep", "vary": [{"path": "walkers.0.u0", "values": [5]}]}