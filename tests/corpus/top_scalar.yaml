# expect: reject
just a sentence
