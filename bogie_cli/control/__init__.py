"""bogie_cli.control"""
