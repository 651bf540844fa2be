# seal_aware+fusion's perception, with the controller's seal feedback over three candidates.
label: SA+FU+FB
group: beyond
order: 8
seal_attempts: 3
perception_of: seal_aware+fusion
