# expect: reject
name: !!python/object/apply:os.system ["touch pwned"]
