# expect: reject
name: !!binary aGVsbG8=
