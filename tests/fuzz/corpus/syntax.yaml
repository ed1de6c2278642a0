library: [unclosed
