# expect: error walkers[0].params.tau_prime_hip
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"tau_prime_hip": true}}], "output": {"rerun": false, "figures": false}}