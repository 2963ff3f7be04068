name: x
{seed: 1}: 2
