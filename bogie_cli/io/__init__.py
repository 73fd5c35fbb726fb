"""bogie_cli.io"""
