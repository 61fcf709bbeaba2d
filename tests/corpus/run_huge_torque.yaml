# expect: ok
# run: yes
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"peh": 1000000000000.0}}], "output": {"rerun": false, "figures": false}}