# expect: reject
