# expect: ok
# run: yes
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "perturbations": [{"walker": "a", "body": "trunk", "force": [1000000000.0, -1000000000.0], "start": 0.1, "duration": 0.1}]}