# expect: reject
name: : t
