# expect: reject
~
