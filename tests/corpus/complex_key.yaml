# expect: reject
? [a, b]
: 1
