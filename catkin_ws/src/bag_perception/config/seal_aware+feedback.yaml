# seal_aware's perception, with the controller's seal feedback: up to three of the
# candidates it predicts will seal, the next tried after a seal failure.
label: SA+FB
group: beyond
order: 6
seal_attempts: 3
perception_of: seal_aware
