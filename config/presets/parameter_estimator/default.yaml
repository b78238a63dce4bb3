source: "MODEL.md 9.4; gamma chosen in docs/controllers.md (estimator section)"
gamma: 1.0
