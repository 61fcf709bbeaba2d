# expect: either output.log_rate
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false, "log_rate": 5e-324}}