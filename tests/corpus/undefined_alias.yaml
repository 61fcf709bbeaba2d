# expect: reject
name: t
duration: *d
