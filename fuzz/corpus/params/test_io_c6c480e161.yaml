geometry: 3
