from rebo_fold.cli import main

main()
