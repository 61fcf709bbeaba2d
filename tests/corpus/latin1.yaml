# expect: reject
name: élève
