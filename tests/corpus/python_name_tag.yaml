# expect: reject
!!python/name:os.system
