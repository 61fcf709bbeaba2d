# expect: reject
name: t
  duration: 5
 walkers: []
