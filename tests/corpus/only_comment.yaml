# expect: reject
# nothing here
