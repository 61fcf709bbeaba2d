# expect: error integration.locate_events
name: t
duration: 1
walkers: [{name: a}]
integration: {locate_events: 1}
