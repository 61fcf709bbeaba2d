# expect: ok
# run: yes
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"g": 1000000.0}}], "output": {"rerun": false, "figures": false}}