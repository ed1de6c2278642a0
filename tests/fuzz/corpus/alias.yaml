gaits: &a [*a]
