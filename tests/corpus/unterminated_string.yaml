# expect: reject
name: "t
duration: 5
