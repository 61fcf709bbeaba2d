# expect: reject
42
