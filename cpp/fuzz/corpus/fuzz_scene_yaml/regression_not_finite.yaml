background: [.nan, 0, 0]
camera: {azimuth: .nan, zoom: .inf}
