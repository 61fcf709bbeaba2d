# expect: reject
name: t
walkers: !!set {a: null}
