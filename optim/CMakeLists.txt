# optim/ arrives with issue 4 (the Adam family over flat buffers).
