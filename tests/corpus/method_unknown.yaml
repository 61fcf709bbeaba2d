# expect: error integration.method
name: t
duration: 1
walkers: [{name: a}]
integration: {method: euler}
