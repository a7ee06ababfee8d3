from barn_gym.pipeline.cli import main

main()
