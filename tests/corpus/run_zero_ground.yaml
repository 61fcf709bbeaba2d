# expect: ok
# run: yes
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"kg": 0.0}}], "output": {"rerun": false, "figures": false}}