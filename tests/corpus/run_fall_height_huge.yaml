# expect: ok
# run: yes
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "integration": {"fall_height": 100.0}}