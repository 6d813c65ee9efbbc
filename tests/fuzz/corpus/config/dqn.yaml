buffer_size: 50000
prioritized: false
n_step: 5
tau: 0.005
optimizer: rmsprop
learning_starts: 1000
---
gamma=0.98
target_sync_every=2000
