# expect: reject
a: &a [*a]
