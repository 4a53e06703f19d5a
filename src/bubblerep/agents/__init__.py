"""Agents: DDPG (PyTorch): networks, replay buffer, update, training loop, policy export."""
